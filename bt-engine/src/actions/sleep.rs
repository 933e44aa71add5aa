//! `Sleep`.

use std::time::Duration;

use crate::node::{NodeResult, StatefulAction};
use crate::status::Status;
use crate::tree::{Ctx, TimerId};

/// Returns RUNNING until `msec` milliseconds of (injected-clock) time have passed since it
/// started, then SUCCESS; `msec="0"` succeeds at once. The wait is a timer on the tree's
/// clock that emits a wake-up when it expires; a halt cancels it (BehaviorTree.CPP's
/// `SleepNode`).
#[derive(Debug, Default)]
pub struct Sleep {
    deadline: Duration,
    timer: Option<TimerId>,
}

impl StatefulAction for Sleep {
    fn on_start(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let msec: u64 = ctx.input("msec")?;
        if msec == 0 {
            return Ok(Status::Success);
        }
        self.deadline = ctx.now() + Duration::from_millis(msec);
        self.timer = Some(ctx.wake_up_at(self.deadline));
        Ok(Status::Running)
    }

    fn on_running(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        if ctx.now() >= self.deadline {
            self.timer = None;
            Ok(Status::Success)
        } else {
            Ok(Status::Running)
        }
    }

    fn on_halted(&mut self, ctx: &mut Ctx<'_>) {
        if let Some(t) = self.timer.take() {
            ctx.cancel_timer(t);
        }
    }
}
