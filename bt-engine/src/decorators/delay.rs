//! `Delay`.

use std::time::Duration;

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::{Ctx, TimerId};

/// Returns RUNNING for `delay_msec` milliseconds of (injected-clock) time, then ticks the
/// child and returns its status until it completes; the next activation waits again. The
/// wait is a timer on the tree's clock that emits a wake-up when it expires (never a
/// thread). The first tick always returns RUNNING, even with `delay_msec="0"` — as in
/// BehaviorTree.CPP, whose timer thread fires after that tick; the wake-up then re-ticks at
/// once in `tickOnce` mode. A halt cancels the timer (BehaviorTree.CPP's `DelayNode`).
#[derive(Debug, Default)]
pub struct Delay {
    started: bool,
    complete: bool,
    deadline: Duration,
    timer: Option<TimerId>,
}

impl Delay {
    fn cancel(&mut self, ctx: &mut Ctx<'_>) {
        if let Some(t) = self.timer.take() {
            ctx.cancel_timer(t);
        }
    }
}

impl Decorator for Delay {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let msec: u64 = ctx.input("delay_msec")?;
        if !self.started {
            self.started = true;
            self.complete = false;
            ctx.set_running();
            self.deadline = ctx.now() + Duration::from_millis(msec);
            self.timer = Some(ctx.wake_up_at(self.deadline));
            return Ok(Status::Running);
        }
        if !self.complete && ctx.now() >= self.deadline {
            self.complete = true;
            self.timer = None;
        }
        if !self.complete {
            return Ok(Status::Running);
        }
        match ctx.tick_child(0)? {
            s @ (Status::Success | Status::Failure) => {
                self.started = false;
                Ok(s)
            }
            Status::Idle => Err(NodeError::new("the child returned IDLE")),
            s => Ok(s),
        }
    }

    fn resume(&mut self) {
        // Kept running across a hot reload: the child runs, so the delay was over.
        self.started = true;
        self.complete = true;
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.started = false;
        self.cancel(ctx);
        ctx.reset_children();
    }
}
