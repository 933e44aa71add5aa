//! `ForceSuccess`.

use crate::node::{Decorator, NodeError, NodeResult};
use crate::status::Status;
use crate::tree::Ctx;

/// Returns SUCCESS when the child completes (SUCCESS or FAILURE); RUNNING and SKIPPED pass
/// through (BehaviorTree.CPP's `ForceSuccessNode`).
#[derive(Debug, Default)]
pub struct ForceSuccess;

impl Decorator for ForceSuccess {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        ctx.set_running();
        match ctx.tick_child(0)? {
            Status::Success | Status::Failure => Ok(Status::Success),
            Status::Idle => Err(NodeError::new("the child returned IDLE")),
            s => Ok(s),
        }
    }
}
