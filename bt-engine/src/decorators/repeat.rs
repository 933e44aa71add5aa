//! `Repeat`.

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks the child up to `num_cycles` times while it succeeds (-1: forever); a failure
/// resets the count and fails. After a cycle whose child completed synchronously from IDLE
/// it yields RUNNING with a wake-up, so `tickOnce` loops on at once while
/// `tickExactlyOnce` needs one tick per cycle (BehaviorTree.CPP 4.10).
#[derive(Debug, Default)]
pub struct Repeat {
    count: i64,
}

impl Decorator for Repeat {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let cycles: i64 = ctx.input("num_cycles")?;
        let more = |count: i64| count < cycles || cycles == -1;
        let mut do_loop = more(self.count);
        ctx.set_running();
        while do_loop {
            let prev = ctx.child_status(0);
            match ctx.tick_child(0)? {
                Status::Success => {
                    self.count += 1;
                    do_loop = more(self.count);
                    ctx.halt_child(0);
                    if prev == Status::Idle && do_loop {
                        ctx.emit_wake_up();
                        return Ok(Status::Running);
                    }
                }
                Status::Failure => {
                    self.count = 0;
                    ctx.halt_child(0);
                    return Ok(Status::Failure);
                }
                Status::Running => return Ok(Status::Running),
                Status::Skipped => {
                    // Skip the decorator too, but keep the count.
                    ctx.halt_child(0);
                    return Ok(Status::Skipped);
                }
                Status::Idle => return Err(NodeError::new("the child returned IDLE")),
            }
        }
        self.count = 0;
        Ok(Status::Success)
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.count = 0;
        ctx.reset_children();
    }
}
