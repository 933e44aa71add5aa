//! `Timeout`.

use std::time::Duration;

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::{Ctx, TimerId};

/// Ticks the child; if it is still RUNNING `msec` milliseconds of (injected-clock) time
/// after the activation started, the child is halted and the decorator returns FAILURE
/// (`msec="0"`: no timeout). BehaviorTree.CPP halts the child from its timer thread and
/// emits a wake-up; here the timer emits the wake-up and the expired child is halted at the
/// start of the next tick, before it would be ticked — the same halt, the same FAILURE, no
/// thread. A halt cancels the timer (BehaviorTree.CPP's `TimeoutNode`).
#[derive(Debug, Default)]
pub struct Timeout {
    started: bool,
    deadline: Option<Duration>,
    timer: Option<TimerId>,
}

impl Timeout {
    fn cancel(&mut self, ctx: &mut Ctx<'_>) {
        if let Some(t) = self.timer.take() {
            ctx.cancel_timer(t);
        }
        self.deadline = None;
    }
}

impl Decorator for Timeout {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let msec: u64 = ctx.input("msec")?;
        if !self.started {
            self.started = true;
            ctx.set_running();
            self.cancel(ctx);
            if msec > 0 {
                let at = ctx.now() + Duration::from_millis(msec);
                self.deadline = Some(at);
                self.timer = Some(ctx.wake_up_at(at));
            }
        }
        if let Some(at) = self.deadline {
            if ctx.now() >= at && ctx.child_status(0) == Status::Running {
                ctx.halt_child(0);
                self.started = false;
                self.cancel(ctx);
                return Ok(Status::Failure);
            }
        }
        match ctx.tick_child(0)? {
            s @ (Status::Success | Status::Failure) => {
                self.started = false;
                self.cancel(ctx);
                Ok(s)
            }
            Status::Idle => Err(NodeError::new("the child returned IDLE")),
            s => Ok(s),
        }
    }

    fn halt(&mut self, ctx: &mut Ctx<'_>) {
        self.started = false;
        self.cancel(ctx);
        ctx.reset_children();
    }
}
