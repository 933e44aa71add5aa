//! `RunOnce`.

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Ticks the child until it completes once; afterwards returns SKIPPED (`then_skip="true"`,
/// the default) or the status the child completed with, without ticking it again. The
/// memory survives halts and lasts as long as the tree instance (BehaviorTree.CPP's
/// `RunOnceNode`).
#[derive(Debug, Default)]
pub struct RunOnce {
    done: Option<Status>,
}

impl Decorator for RunOnce {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let skip = ctx.try_input::<bool>("then_skip")?.unwrap_or(true);
        if let Some(s) = self.done {
            return Ok(if skip { Status::Skipped } else { s });
        }
        ctx.set_running();
        match ctx.tick_child(0)? {
            s @ (Status::Success | Status::Failure) => {
                self.done = Some(s);
                Ok(s)
            }
            Status::Idle => Err(NodeError::new("the child returned IDLE")),
            s => Ok(s),
        }
    }
}
